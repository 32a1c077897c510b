<robot name="massless"><link name="base"/><link name="arm"/><link name="tip"/>
<joint name="shoulder" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
<joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/></joint></robot>
