"""Marker-model files shipped with mocapfda (``mocapfda.model.load_model(name)``)."""
