"""Exit codes of the ``walkctl`` command."""

OK = 0
#: an unexpected internal error (a bug): the traceback is shown
INTERNAL_ERROR = 1
#: bad input: YAML syntax, unknown or missing field, value out of bounds, unknown plugin, bad option
CONFIG_ERROR = 2
#: the run ended early: the robot fell, no impact, singular linearization, fixed point not found
FELL = 3
#: a reference trajectory could not be tuned
TUNING_FAILED = 4
#: a result file is missing or lacks what the command needs
RESULT_FILE_ERROR = 5
#: a controller design has no solution (infeasible LMI, a theorem's condition fails)
DESIGN_FAILED = 6
#: walkctl reproduce: a claim no longer gives the verdict its manifest documents (or differs from --against)
REPRODUCTION_CHANGED = 7
#: walkctl simulate: every step was walked, but not as a robot could (the feasibility verdict names the first
#: violation: a torque beyond its actuator's limit, slipping, a joint out of range...); a walk that
#: ``simulation.stop_on`` ended at its violation exits FELL
INFEASIBLE = 8
#: walkctl check-plugin: the plugin fails one of its contracts (the report names it)
CHECK_FAILED = 9
#: a sweep was interrupted (Ctrl-C, SIGTERM, a crashed worker); resume it with --resume
INTERRUPTED = 130
