<robot name="fz">
  <link name="l0"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="l8"/>
  <link name="l9"/>
  <link name="l10"/>
  <link name="l11"/>
  <link name="l12"/>
  <link name="l13"/>
  <joint name="f1" type="fixed"><parent link="l0"/><child link="l1"/><origin xyz="-0.2329 0.4346 0.4433" rpy="-2.5915 1.2871 -0.5947441690215918"/></joint>
  <joint name="j0" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.0000 0.0 -0.2187" rpy="-0.6242 -1.5708 -0.2870"/><axis xyz="1.0000 0.0000 0.0"/></joint>
  <joint name="f3" type="fixed"><parent link="l2"/><child link="l3"/><origin xyz="0.0000 0.0000 0.0" rpy="2.3458 1.0551 -2.0013"/></joint>
  <joint name="f4" type="fixed"><parent link="l3"/><child link="l4"/><origin xyz="0.0000 0.0 0.0" rpy="-0.9069566483112017 -1.1471 0.4442"/></joint>
  <joint name="j1" type="prismatic"><parent link="l4"/><child link="l5"/><origin xyz="0.3359 0.15524972837148465 -0.1360" rpy="-1.5707963267948966 0.0000 -1.5708"/><axis xyz="1.0 0.0000 0.0"/><limit lower="-0.0040689798778899" upper="0.3443586350722484" effort="1" velocity="1"/></joint>
  <joint name="f6" type="fixed"><parent link="l5"/><child link="l6"/><origin xyz="0.0000 0.0000 0.0" rpy="2.896255509027424 -1.5708 0.1673170682529621"/></joint>
  <joint name="f7" type="fixed"><parent link="l6"/><child link="l7"/><origin xyz="-0.1068 0.3218 0.2428" rpy="0.0000 0.0000 0.0000"/></joint>
  <joint name="j2" type="continuous"><parent link="l7"/><child link="l8"/><origin xyz="0.3483381611409876 -0.0392 -0.0843" rpy="2.2533005059267923 1.5708 -0.1501"/><axis xyz="0.0 0.0000 2.0000"/></joint>
  <joint name="f9" type="fixed"><parent link="l8"/><child link="l9"/><origin xyz="-0.1258 -0.3214 0.0855" rpy="-0.6415 1.5708 -2.5831108569891055"/></joint>
  <joint name="j3" type="revolute"><parent link="l9"/><child link="l10"/><origin xyz="0.0000 0.0 0.3294" rpy="0.0000 0.0000 0.0000"/><axis xyz="1.0000001311839868 0.0 0.0000"/><limit lower="1.2182" upper="1.3768199811454886" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l10"/><child link="l11"/><origin xyz="0.0000 0.0000 0.0000" rpy="-0.008118927263970122 -1.5708 -0.6749"/><axis xyz="-1.0000 0.0000 0.0000"/><limit lower="-0.1081" upper="2.8912199871731934" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l11"/><child link="l12"/><origin xyz="-0.0000 0.0000 -4.767952687397396e-09" rpy="0.0000 0.0000 -1.011348634631361e-12"/><axis xyz="0.0 1.0000 0.0000"/><limit lower="-1.5670" upper="-0.13093534256859307" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l12"/><child link="l13"/><origin xyz="-0.3132 -0.4692 0.0044" rpy="-0.6283977622865868 -1.5707963269465421 0.1418"/></joint>
</robot>
