"""FMI packaging: the FMUs' variable tables, their behaviour (``occupant``, ``seat``) on the shared
call-order machine, the pythonfmu backend, the build (``build`` loads ``build/fmu_build.py``), the
system structures, and the hosts (fmpy, libcosim) the project runs its FMUs in."""
