"""The native FMUs: the Numba kernels compiled ahead of time behind C entry points, linked with the
project's own C FMI 2.0 layer (``build/native/``). No Python, NumPy or Numba at run time.

- ``memory``: the layout of an instance's memory block and of the data file in the FMU's resources;
- ``occupant_engine``, ``seat_engine``: what LumbarSpine.fmu and the seat FMUs compute, as Numba
  functions on flat arrays (the same kernels the API runs);
- ``occupant_entries``, ``seat_entries``: their C entry points (``cfunc``s ``engine_init`` and
  ``engine_step``), which carve the memory block into arrays (``carve``, ``pointer``);
- ``objects``: the entry points as object code for linux64, win64, darwin64, aarch64-linux and
  aarch64-darwin (llvmlite).

``build/native_build.py`` compiles and links them into the FMUs' binaries.
"""
