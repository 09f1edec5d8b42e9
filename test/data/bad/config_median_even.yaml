preprocess:
  median_window: 4
