set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/table3.svg'
set title "NG (eNAC) with gradient ascent and Rprop"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set logscale x
set style fill transparent solid 0.2 noborder
plot 'docs/figures/table3.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/table3.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'table3-enac-gd-0.001', \
     'docs/figures/table3.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/table3.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'table3-enac-gd-0.01', \
     'docs/figures/table3.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, 'docs/figures/table3.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'table3-enac-gd-0.1', \
     'docs/figures/table3.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, 'docs/figures/table3.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'table3-enac-rprop'
