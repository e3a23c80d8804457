"""The books that cases of several areas cite, named once."""

__all__ = ["HP", "RAO"]

RAO = "Rao, Mechanical Vibrations, 6th ed. (SI)"
HP = "Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, 2nd ed."
