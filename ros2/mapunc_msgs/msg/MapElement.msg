uint32 element_id  # stable across maps while the element is tracked
float32[<=8] class_probabilities  # same order as ProbVectorMap.class_names; sums to 1
float32 score  # detection confidence in [0, 1]
bool closed  # true: closed polygon (last vertex joins the first)
MapVertex[<=100] vertices
