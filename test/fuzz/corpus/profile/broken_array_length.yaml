bed_size_mm: [200, 200, 200]
