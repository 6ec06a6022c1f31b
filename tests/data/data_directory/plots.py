# a stand-in plots.py: data_directory_test checks that a --data-dir folder shadows the shipped one
