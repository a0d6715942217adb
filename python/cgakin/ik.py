"""cgakin.ik: the ik layer (see DESIGN.md section 1)."""
