<!-- A wall-mounted arm in a world frame 40 m away: the first axis 7e-6 rad off the base's x (a rounded pi/2 in the
     mount's rpy). The base x made normal to that axis cancelled to a frame 0 2.85e-11 rad from orthonormal, 1.2e-9 m
     at the tip, and the converter refused the file with exit 4 (a review). -->
<robot name="wall_mount">
  <link name="world"/><link name="mount"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool0"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="mount"/><origin xyz="40 8 1.2" rpy="0 1.5708 0"/></joint>
  <joint name="j1" type="revolute"><parent link="mount"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2" rpy="1.5708 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l3"/><child link="tool0"/><origin xyz="0.3 0 0"/></joint>
</robot>
