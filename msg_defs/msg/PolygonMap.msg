# A polygonal environment: free space is the boundary polygon minus the holes.
# The source and sink are segments lying on the boundary; BLUE travels from
# the source segment to the sink segment. Coordinates in header.frame_id, metres.
std_msgs/Header header
geometry_msgs/Polygon boundary   # outer boundary, a simple polygon (z ignored)
geometry_msgs/Polygon[] holes    # obstacles inside the boundary, pairwise disjoint
geometry_msgs/Point source_a     # source segment, first end
geometry_msgs/Point source_b     # source segment, second end
geometry_msgs/Point sink_a       # sink segment, first end
geometry_msgs/Point sink_b       # sink segment, second end
