# Placeholder until the analysis lands: src/analysis/ owns this file.
