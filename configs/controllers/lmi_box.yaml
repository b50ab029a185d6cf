# LMI design (5.2) over the bounding box of mu(t) (8 vertices), decay rate 1/s, smallest ||K||.
kind: lmi
polytope: box
decay_rate: 1.0
