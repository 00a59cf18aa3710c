{layer_height_mm: 0.1, collision_model: urdf, seam_position: rear}
