"""Drawing helpers below every view: themes, palettes, pens, fonts and fast curves."""
