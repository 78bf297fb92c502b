"""The numpy oracle: the model and the controller written independently of derive/, to check the C against."""
