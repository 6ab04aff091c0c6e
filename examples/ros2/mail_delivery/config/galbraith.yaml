# The Galbraith loop, as the localizer knows it: the colour codes of the palette (RGB, flattened: green,
# orange, purple, yellow) and each office's colour, by its index in the palette, in travel order.
localizer:
  ros__parameters:
    colour_codes: [72.0, 255.0, 72.0, 255.0, 174.0, 0.0, 145.0, 145.0, 255.0, 255.0, 255.0, 0.0]
    office_colours: [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3]
