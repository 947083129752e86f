; Three parcels to three rooms.  The lab is locked and its key is in the
; storeroom, which is itself locked; the storeroom key is at reception.
; The robot should end up back in the corridor.
(define (problem delivery-p02)
  (:domain delivery)
  (:objects
    courier - robot
    reception corridor lab storeroom meeting-room office - room
    front-door lab-door store-door meeting-door office-door - door
    parcel1 parcel2 parcel3 - parcel
    lab-key store-key - key)
  (:init
    (robot-in courier reception)
    (connects front-door reception corridor) (connects front-door corridor reception)
    (connects lab-door corridor lab) (connects lab-door lab corridor)
    (connects store-door corridor storeroom) (connects store-door storeroom corridor)
    (connects meeting-door corridor meeting-room) (connects meeting-door meeting-room corridor)
    (connects office-door meeting-room office) (connects office-door office meeting-room)
    (unlocked front-door)
    (locked lab-door)
    (locked store-door)
    (unlocked meeting-door)
    (unlocked office-door)
    (opens lab-key lab-door)
    (opens store-key store-door)
    (item-in store-key reception)
    (item-in lab-key storeroom)
    (item-in parcel1 reception)
    (item-in parcel2 reception)
    (item-in parcel3 office))
  (:goal (and
    (item-in parcel1 lab)
    (item-in parcel2 storeroom)
    (item-in parcel3 meeting-room)
    (robot-in courier corridor))))
