# LMI design (5.2) over the convex hull of the samples of mu(t), decay rate 1/s, smallest ||K||.
kind: lmi
polytope: prism
decay_rate: 1.0
