{name: x, convention: standard, units: {length: mm, angle: deg}, joints: [{type: revolute, a: 0, alpha: 0, d: 0, theta: 0}]}
,
