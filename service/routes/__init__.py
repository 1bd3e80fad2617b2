"""HTTP routes: thin plain ``def`` functions that call library code."""
