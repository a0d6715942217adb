"""cgakin.geometry: the geometry layer (see DESIGN.md section 1)."""
