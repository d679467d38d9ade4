"""``comcore bench``: scaling, the multi-agent path finding peers, and the standard instances."""
