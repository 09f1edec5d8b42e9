noise:
  sigma_range: 0.02
preprocess:
  range_bias: [0.01, 0.001]
  deskew: true
