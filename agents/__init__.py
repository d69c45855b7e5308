"""kinetosis.agents: baseline controllers and thin stable-baselines3 factories behind one Controller protocol."""
