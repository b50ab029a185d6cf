"""Building and running experiments: the library behind ``walkctl simulate``, ``tune-trajectory``, ``poincare``."""

from .build import (
                  BuildCache,
                  Built,
                  build,
                  build_plant,
                  build_reference,
                  build_robot,
                  initial_posture,
                  initial_state,
                  push_events,
                  specs_used,
                  start_time,
)
from .run import (
                  PoincareRun,
                  SimulationRun,
                  TuneRun,
                  analyse_walk,
                  output_path,
                  poincare_analysis,
                  run_poincare,
                  run_simulation,
                  simulation_options,
                  tune_trajectory,
                  walk,
)

__all__ = ["BuildCache", "Built", "PoincareRun", "SimulationRun", "TuneRun", "analyse_walk", "build", "build_plant",
           "build_reference", "build_robot", "initial_posture", "initial_state",
           "output_path", "poincare_analysis", "push_events",
           "run_poincare", "run_simulation", "simulation_options", "specs_used", "start_time", "tune_trajectory",
           "walk"]
