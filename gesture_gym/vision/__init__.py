"""Frame sources, the MediaPipe hand tracker, and where its model comes from."""
