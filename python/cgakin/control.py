"""cgakin.control: the control layer (see DESIGN.md section 1)."""
