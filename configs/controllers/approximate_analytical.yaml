kind: approximate_analytical
poles: [-8.0, -9.0, -10.0, -11.0]
