# Small drivers built on the library, each with its scene files.
