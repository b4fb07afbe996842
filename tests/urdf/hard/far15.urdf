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
  <link name="l14"/>
  <link name="l15"/>
  <link name="l16"/>
  <joint name="j0" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0.4647639690635196 0.3127501223638973 0.02837797584196322" rpy="2.438759436541136 1.1318079853091025 -2.8219027345661174"/><axis xyz="1.0 0.0 0.0"/><limit lower="0.7733973178232278" upper="2.74263552395912" effort="1" velocity="1"/></joint>
  <joint name="j1" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="-0.14992107624234818 -0.36846911551529926 0.47005260845707486" rpy="1.0682056040934507 -1.5707963267948966 3.0833696646458453"/><axis xyz="0.0 0.0 1.0"/></joint>
  <joint name="f3" type="fixed"><parent link="l2"/><child link="l3"/><origin xyz="0.0 0.0 0.0" rpy="3.617568078626565e-08 -1.921769374513664e-07 -7.699796820793422e-07"/></joint>
  <joint name="f4" type="fixed"><parent link="l3"/><child link="l4"/><origin xyz="0.03644638485382379 -0.48277295217706895 0.3963333411694441" rpy="3.141592653589793 3.141592653589793 3.141592653589793"/></joint>
  <joint name="j2" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.35397681833972583 0.28078916657537567 -0.07054779209772244" rpy="-0.9760618962081136 1.5707963274056247 0.7045679860498923"/><axis xyz="0.0 0.0 1.0"/><limit lower="0.7401582546597789" upper="1.4513501337545642" effort="1" velocity="1"/></joint>
  <joint name="f6" type="fixed"><parent link="l5"/><child link="l6"/><origin xyz="2.585741959824296e-13 -9.692354578674913e-13 6.270998139221374e-13" rpy="1.3470530684811592 -1.5707963267948966 -0.80332469544356"/></joint>
  <joint name="j3" type="revolute"><parent link="l6"/><child link="l7"/><origin xyz="0.0 0.0 -0.08462002672414992" rpy="4.434042372856255e-07 1.0958352015117319e-08 6.436733880855639e-08"/><axis xyz="-1.0 0.0 0.0"/><limit lower="-2.790863117859458" upper="-0.12335477695790653" effort="1" velocity="1"/></joint>
  <joint name="f8" type="fixed"><parent link="l7"/><child link="l8"/><origin xyz="-0.41675679902299734 0.40122711399112787 -0.06188257136120123" rpy="-1.5707963267948966 1.5707963267948966 -1.5707963267948966"/></joint>
  <joint name="j4" type="revolute"><parent link="l8"/><child link="l9"/><origin xyz="0.0 0.0 0.4796402964613975" rpy="6.2895431504679364e-09 -3.2227463707370073e-10 1.3418474834597688e-11"/><axis xyz="-1.0 0.0 0.0"/><limit lower="-1.093724609822759" upper="-0.8293410756525845" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l9"/><child link="l10"/><origin xyz="0.0 0.0 -0.4216958591154727" rpy="-1.2871859244170691 0.8354304287857222 0.08117912000328031"/><axis xyz="-0.871951472608376 -2.3798467593970725 0.388837813255025"/><limit lower="0.5594056675537455" upper="2.7562024377118752" effort="1" velocity="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l10"/><child link="l11"/><origin xyz="0.0 0.0 0.11148514793523723" rpy="0.0 0.0 0.0"/><axis xyz="0.0 0.0 1.0000000000027462"/><limit lower="-0.6613250614433488" upper="-0.6411744783625863" effort="1" velocity="1"/></joint>
  <joint name="j7" type="continuous"><parent link="l11"/><child link="l12"/><origin xyz="0.4062210663514856 -0.4040781516950873 -0.2819102823750864" rpy="-0.3513670138022684 1.5707963267948966 2.5370420134967775"/><axis xyz="0.0 0.0 1.0"/></joint>
  <joint name="f13" type="fixed"><parent link="l12"/><child link="l13"/><origin xyz="0.0 0.0 0.0" rpy="3.0624794641223163 -0.24156571732639054 1.0928492014668665"/></joint>
  <joint name="f14" type="fixed"><parent link="l13"/><child link="l14"/><origin xyz="-0.22922231049354402 -0.3490684463617516 0.43894080412088887" rpy="-0.8572615666129173 -0.47440608833277187 2.3768164472912883"/></joint>
  <joint name="j8" type="continuous"><parent link="l14"/><child link="l15"/><origin xyz="0.0 0.0 -0.43572861584337486" rpy="1.2794194774318512 1.5707963266475131 3.0829630866505386"/><axis xyz="1.0 0.0 0.0"/></joint>
  <joint name="tool" type="fixed"><parent link="l15"/><child link="l16"/><origin xyz="-0.3629159893932873 -0.3982595336452256 0.0019686478007640007" rpy="0.0 0.0 0.0"/></joint>
</robot>
