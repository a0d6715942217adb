"""cgakin.vision: the vision layer (see DESIGN.md section 1)."""
