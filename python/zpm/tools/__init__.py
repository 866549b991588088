"""The ``zpm`` command line and what results files record about the code and machine that made them."""
