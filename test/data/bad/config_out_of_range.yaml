corners:
  min_angle_deg: 170
