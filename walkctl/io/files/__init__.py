"""The result files walkctl writes and reads, one module per result kind (:mod:`.walk`, :mod:`.reference`,
:mod:`.poincare`, :mod:`.sweep`, :mod:`.study`) over the shared schema (:mod:`.schema`) and units table
(:mod:`.dataset_units`); ``docs/result-format.md`` describes the files."""
