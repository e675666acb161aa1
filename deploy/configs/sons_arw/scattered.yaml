# sons-arw with the scattered start: the SoNS self-organises from the decentralised start area.
world:
  sons_start:
    kind: scattered
