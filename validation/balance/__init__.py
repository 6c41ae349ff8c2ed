"""Chapter ``balance``: an independent numpy check of the balance indicators the core reports
(``pantin balance run``): the whole-body centre of mass from the bodies' masses and centres, the
support polygon as the convex hull of the contact points (Andrew's monotone chain, written here),
the centre of pressure as the force-weighted mean of the contact points and inside the polygon,
the capture point p + v/ω of the linear inverted pendulum with ω = √(g/h), and the signed
stability margins (distance to the polygon's boundary, positive inside)."""
