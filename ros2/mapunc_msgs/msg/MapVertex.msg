# One vertex of a map element: Laplace location (x_m, y_m) and scale
# (b_x_m, b_y_m) per axis, in the map's frame. Standard deviation = sqrt(2) * b.
float32 x_m
float32 y_m
float32 b_x_m
float32 b_y_m
