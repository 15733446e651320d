"""Figures of the games (matplotlib, Agg backend; no pyplot state)."""
