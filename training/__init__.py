"""kinetosis.training: the command-line tools (analyze, world, train, evaluate, ...), reports and plots."""
