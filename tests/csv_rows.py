"""The rows of the program's CSV files (observations.csv, volumes.csv), as
lists of numbers, without the header."""


def csv_rows(path):
    with open(path) as f:
        return [list(map(float, line.split(","))) for line in f.read().splitlines()[1:]]
