"""What a run writes: the dataset, checkpoints, the output folder and the one atomic write."""
