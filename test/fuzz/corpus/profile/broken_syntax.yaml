layer_height_mm: [0.2
