# Placeholder until the renderer lands: src/render/ owns this file.
