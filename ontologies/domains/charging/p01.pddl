; Scan the lab and the hallway and finish at the dock.  The robot starts at
; the dock with 40% charge, so it must charge and come back between the scans.
(define (problem charging-p01)
  (:domain charging)
  (:objects
    rover - robot
    dock-room lab hallway - location
    dock-lab-route dock-hall-route lab-hall-route - route)
  (:init
    (robot-at rover dock-room)
    (has-dock dock-room)
    (= (battery rover) 40)
    (= (battery-capacity rover) 100)
    (= (scan-energy rover) 5)
    (joins dock-lab-route dock-room lab) (joins dock-lab-route lab dock-room) (= (energy-cost dock-lab-route) 30)
    (joins dock-hall-route dock-room hallway) (joins dock-hall-route hallway dock-room) (= (energy-cost dock-hall-route) 30)
    (joins lab-hall-route lab hallway) (joins lab-hall-route hallway lab) (= (energy-cost lab-hall-route) 50))
  (:goal (and
    (inspected lab)
    (inspected hallway)
    (robot-at rover dock-room))))
