"""Built-in particle shifting laws."""
