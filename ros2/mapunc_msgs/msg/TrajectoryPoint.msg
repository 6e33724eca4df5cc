# One future step: Laplace location and scale per axis, global frame.
float32 x_m
float32 y_m
float32 b_x_m
float32 b_y_m
