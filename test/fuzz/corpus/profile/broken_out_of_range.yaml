layer_height_mm: -1
