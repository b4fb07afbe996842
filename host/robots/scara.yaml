# Generic SCARA (RRPR), exactly as given in the reference paper.
#
# Sources:
#  - D-H parameters: Table I(d) of the reference paper
#    (/work/shared/paper/parallel-evolutionary-ik.txt), copied exactly:
#    standard D-H, lengths in mm, angles in deg. Joint 3 is prismatic with
#    theta = 0 and constant d offset 0 (the paper lists d3 as the variable).
#  - Joint limits: the paper gives none and names no model. Revolute ranges are
#    typical SCARA values (J1 +-160, J2 +-150, J4 +-360 as on common 4-axis SCARAs);
#    J2 Table II(d) values are 89.98, 121.64, -41.41, 74.05 and J1 are -33.48..157.57.
#    d3 range [-550, 100] mm, chosen to contain every printed Table II(d) d3 value
#    (-34.5, 85.5, 25.5, -314.5) AND the d3 its printed pose needs: with this D-H
#    z = -(d3 + 114.5), so rows 1 and 4 (z = 120, 400) need d3 = -234.5 and -514.5;
#    the printed -34.5 / -314.5 are both exactly 200 mm off (apparent misprints;
#    x, y match to < 1 mm). Much wider than a real SCARA quill stroke (typically
#    150..400 mm); it exists only to admit Table II.
#  - home: zeros (inside all limits).
name: scara
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute,  a: 250, alpha: 0,   d: 0,     theta: 0, min: -160, max: 160}
  - {type: revolute,  a: 350, alpha: 180, d: 0,     theta: 0, min: -150, max: 150}
  - {type: prismatic, a: 0,   alpha: 0,   d: 0,     theta: 0, min: -550, max: 100}
  - {type: revolute,  a: 0,   alpha: 0,   d: 114.5, theta: 0, min: -360, max: 360}
home: [0, 0, 0, 0]
