segmenter: abd
ada:
  alpha: 0.0001
  q_slope: 0.0003
breakpoints:
  lambda_deg: 10
  max_gap_beams: 1
  min_cluster_points: 3
circles:
  covariance: propagated
  ellipses: false
  initial_guess: algebraic
  max_iterations: 50
  max_radius: 1.5
  method: lm
  min_points: 5
  min_radius: 0.05
  residual: geometric
corners:
  dedup_distance: 0.1
  max_angle_deg: 150
  min_angle_deg: 30
  real_max_distance: 0.2
  virtual_corners: true
  virtual_max_distance: 2
curvature:
  k_max: 10
  k_min: 3
  smoothing_sigma: 0
  u_k: 0.03
dietmayer:
  c0: 0.1
edges:
  enabled: true
  same_line_distance: 0.05
kf:
  alpha: 0.0001
  q: 300
lee:
  threshold: 0.05
lines:
  corner_margin: 1
  max_end_outliers: 2
  max_split_depth: 8
  method: tls
  min_length: 0.25
  min_points: 6
  model_sigma: 0.005
  refine_radius: 3
  significance: 0.001
noise:
  sigma_bearing: 0
  sigma_range: 0.01
preprocess:
  beam_time: 0
  deskew: false
  median_window: 0
  motion: auto
  range_bias: []
  reference: first
  rotation_period: 0.0133333
santos:
  beta_deg: 60
  c0: 0.1
segmentation:
  classifier: fit
  corner_threshold: 0.06
  curve_mean_min: 0.02
  curve_ratio_min: 0.1
  curve_ss_max: 0.1
  nms_radius: 0
segments:
  alpha: 0.0001
  q_angle: 3
  q_range: 1e-06
