# Experience hint library: category-level disambiguation cues for the
# experience prompt channel. At episode start the first L_max hints of the
# target's list are put into the prompts (so order the lists by usefulness).
#
# Each hint:
#   text      a short cue in plain words, no digits: it must hold for the
#             category everywhere, never for one place, pose or step;
#   confuses  the look-alike category the cue tells apart from the target
#             (null for a general cue). The text names that look-alike in
#             plain words, so a model reading only the prompt can tell which
#             confusion it addresses.

chair:
  - text: "A chair has a backrest. A seat with no backrest is a stool, not a chair."
    confuses: stool
  - text: "Only an object standing in the room counts; a chair seen in a mirror does not."
    confuses: mirror
  - text: "Dining chairs, office chairs and armchairs all count as chairs."
    confuses: null

bed:
  - text: >-
      A bed is a flat mattress with pillows and bedding, usually in a bedroom. A sofa
      has a backrest and seat cushions and usually stands in a living room.
    confuses: sofa
  - text: "Only a bed standing in the room counts; a bed seen in a mirror does not."
    confuses: mirror
  - text: "A bed is large and long enough to lie on; a low table or a chest is not a bed."
    confuses: low_table

plant:
  - text: >-
      A plant has real leaves and grows in a pot or a planter. A picture of a plant
      hanging on the wall does not count.
    confuses: picture_frame
  - text: "Only a plant standing in the room counts; a plant seen in a mirror does not."
    confuses: mirror
  - text: "Potted plants of any size count, including small ones on a shelf or a table."
    confuses: null

toilet:
  - text: >-
      A toilet is a low bowl with a seat, standing on the bathroom floor. A sink sits
      at waist height on a counter or on the wall.
    confuses: sink
  - text: "A bathtub is long and open at the top; it is not a toilet."
    confuses: bathtub
  - text: "Only a toilet standing in the room counts; a toilet seen in a mirror does not."
    confuses: mirror

tv_monitor:
  - text: >-
      A television or a monitor is a dark, glossy screen on a stand, a desk or a wall
      mount. A picture frame shows a printed image inside a visible border.
    confuses: picture_frame
  - text: >-
      A mirror shows a reflection of the room and changes as you move; it is not a
      screen.
    confuses: mirror
  - text: "A computer monitor on a desk counts as much as a television."
    confuses: null

sofa:
  - text: >-
      A sofa seats several people and has a backrest and arms. A bench is a hard seat,
      usually without cushions or a backrest.
    confuses: bench
  - text: "An ottoman is a low padded seat with no backrest; it is not a sofa."
    confuses: ottoman
  - text: >-
      A bed is a flat mattress with pillows and bedding, usually in a bedroom; a sofa
      has a backrest along its whole length.
    confuses: bed
  - text: "Only a sofa standing in the room counts; a sofa seen in a mirror does not."
    confuses: mirror
