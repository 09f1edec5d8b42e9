lines:
  min_points: many
