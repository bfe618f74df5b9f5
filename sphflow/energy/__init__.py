"""The energy budget: its terms and rates, their integrals over the steps, and one run's budget."""
