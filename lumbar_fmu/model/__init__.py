"""Model assembly: the parameter sets, the arrays the kernels take (``assembly.build_model``) and
the occupant a run is for (``occupant.Occupant``)."""
