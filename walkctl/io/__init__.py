"""Input and output: experiment YAML (:mod:`.experiment`) and HDF5 results (:mod:`.hdf5`)."""
