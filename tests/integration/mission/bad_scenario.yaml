# A scenario with a misspelt key: `labmm sim` must refuse it (exit 2) naming the key.
objekt:
  mass_kg: 0.5
