"""pygame drawing: panels shared by the live window and the replay video."""
