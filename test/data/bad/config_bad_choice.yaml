circles:
  method: magic
