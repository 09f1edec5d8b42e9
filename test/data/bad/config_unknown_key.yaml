lines:
  min_pts: 3
