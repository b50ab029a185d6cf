# The 4-link of section 2.1.2 with the project defaults: thigh and shank uniform rods of 2.5 kg, 0.5 m.
kind: four_link
