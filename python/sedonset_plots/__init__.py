"""Plots of sedonset's study outputs; `python3 -m sedonset_plots KIND DIR` (see __main__)."""
