layer_hieght_mm: 0.2
