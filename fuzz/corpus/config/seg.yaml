segmenter: kf
kf:
  q: 100
