"""Scenes the add-on builds to measure materials: the furnace grid and its renders."""
