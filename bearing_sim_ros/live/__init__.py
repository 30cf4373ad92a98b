"""Live views of the stream outside ROS: the Foxglove WebSocket server (server.py, needs the
extra 'live'), its message schemas (schemas.py) and the Foxglove layout (layout.py)."""
