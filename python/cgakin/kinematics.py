"""cgakin.kinematics: the kinematics layer (see DESIGN.md section 1)."""
