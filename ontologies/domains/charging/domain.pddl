; A mobile inspection robot drives along routes between locations and scans
; checkpoints.  Driving a route, in either direction, uses up battery
; charge equal to the route's energy cost, each scan uses a fixed amount,
; and the battery can be charged back to full only at a location with a
; charging dock.  Charge is measured in percent of a full battery.
(define (domain charging)
  (:requirements :typing :numeric-fluents)
  (:types
    robot
    location
    route)
  (:predicates
    (robot-at ?r - robot ?l - location)
    (joins ?p - route ?from - location ?to - location)
    (has-dock ?l - location)
    (inspected ?l - location))
  (:functions
    (battery ?r - robot)
    (battery-capacity ?r - robot)
    (scan-energy ?r - robot)
    (energy-cost ?p - route))

  (:action drive
    :parameters (?r - robot ?p - route ?from - location ?to - location)
    :precondition (and (robot-at ?r ?from)
                       (joins ?p ?from ?to)
                       (>= (battery ?r) (energy-cost ?p)))
    :effect (and (robot-at ?r ?to)
                 (not (robot-at ?r ?from))
                 (decrease (battery ?r) (energy-cost ?p))))

  (:action inspect
    :parameters (?r - robot ?l - location)
    :precondition (and (robot-at ?r ?l)
                       (>= (battery ?r) (scan-energy ?r)))
    :effect (and (inspected ?l)
                 (decrease (battery ?r) (scan-energy ?r))))

  (:action recharge
    :parameters (?r - robot ?l - location)
    :precondition (and (robot-at ?r ?l)
                       (has-dock ?l)
                       (< (battery ?r) (battery-capacity ?r)))
    :effect (assign (battery ?r) (battery-capacity ?r))))
