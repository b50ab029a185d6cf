# LMI design (5.2) over the 6-vertex triangular prism of Fig. 5.1b containing mu(t) (half the box's volume;
# the convex hull of lmi_prism is about 200 times smaller still), decay rate 1/s, smallest ||K||.
kind: lmi
polytope: prism6
decay_rate: 1.0
