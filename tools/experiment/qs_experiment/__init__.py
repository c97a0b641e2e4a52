"""The learning experiment: series of seeded matches whose learned weights carry over."""
